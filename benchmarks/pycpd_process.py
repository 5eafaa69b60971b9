"""The baseline process of bench_cpd.py: pycpd on the same files, what a user would write.

``python pycpd_process.py TRAIN.json TEST.json SPACE ITERATIONS LAM BETA W OUT.npy`` loads both
NodeSets, builds the same point sets as ``tsreg register --space SPACE`` (tangent: each node's
arc-length fraction * (M - 1) * 10, M the training's node count, and the unwrapped segment angle
in degrees, test angles shifted by whole turns towards the training ones; cartesian: the
nodes), runs pycpd's DeformableRegistration for exactly ITERATIONS iterations and saves the
moved training points. It imports only json, numpy and pycpd.
"""

import json
import sys

import numpy as np
from pycpd import DeformableRegistration


def nodes(path: str) -> np.ndarray:
    with open(path, encoding="utf-8") as fh:
        return np.asarray(json.load(fh)["nodes"], dtype=np.float64)


def angles(points: np.ndarray) -> np.ndarray:
    d = np.diff(points[:, :2], axis=0)
    a = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return np.append(a, a[-1])


def fractions(points: np.ndarray) -> np.ndarray:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    out: np.ndarray = s / s[-1]
    return out


def tangent_points(points: np.ndarray, a: np.ndarray, span: int) -> np.ndarray:
    return np.column_stack([fractions(points) * (span - 1) * 10.0, np.degrees(a)])


def main() -> None:
    train, test, space, iterations, lam, beta, w, out = sys.argv[1:9]
    Y, X = nodes(train), nodes(test)
    if space == "tangent":
        ya, xa = angles(Y), angles(X)
        xa += 2.0 * np.pi * np.round((ya.mean() - xa.mean()) / (2.0 * np.pi))
        Y, X = tangent_points(Y, ya, len(Y)), tangent_points(X, xa, len(Y))
    reg = DeformableRegistration(
        X=X,
        Y=Y,
        alpha=float(lam),
        beta=float(beta),
        w=float(w),
        max_iterations=int(iterations),
        tolerance=0.0,
    )
    moved, _ = reg.register()
    np.save(out, moved)


if __name__ == "__main__":
    main()
