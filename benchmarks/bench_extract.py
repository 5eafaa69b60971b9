"""Frames per second of `extract` (tracking on) against bare rosbags read + decode, same run.

Generates a long knotting recording (> 300 frames of 640 x 480, ROS 2 mcap storage) in a
temporary folder, raw images and then JPEG colour with compressedDepth PNG, and times both on
each; the bare decode of the compressed one includes Pillow's decoding, as extract's does. Both
run on one core with one BLAS thread (benchmarks/results.py ``single_core``).
"""

import io
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

os.environ["OMP_NUM_THREADS"] = "1"  # for the libraries loaded later as well
os.environ["OPENBLAS_NUM_THREADS"] = "1"

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import single_core, verdict, window

AIM = 60.0  # frames/s on one core


def _pixels(msg: Any) -> None:
    if hasattr(msg, "format"):  # CompressedImage: what extract decodes with
        from PIL import Image

        data = bytes(msg.data)
        np.asarray(Image.open(io.BytesIO(data[12:] if "compressedDepth" in msg.format else data)))
        return
    dtype = np.uint8 if msg.encoding in {"rgb8", "bgr8"} else np.uint16
    rows = np.frombuffer(msg.data, np.uint8).reshape(msg.height, msg.step)
    width = int(msg.width) * (3 if dtype == np.uint8 else 2)
    rows[:, :width].copy().view(dtype)


def bare_decode(path: Path) -> int:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    frames = 0
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        conns = [c for c in reader.connections if "Image" in c.msgtype]
        for conn, _, data in reader.messages(connections=conns):
            _pixels(reader.deserialize(data, conn.msgtype))
            frames += "image_color" in conn.topic
    return frames


def _timed(path: Path, cfg: Any) -> tuple[int, float, float, Any]:
    from tsreg_cli.extract import extract

    # Best of three, alternating, so that a busy machine hurts both alike.
    bare, full, frames, result = float("inf"), float("inf"), 0, None
    for _ in range(3):
        t0 = time.perf_counter()
        frames = bare_decode(path)
        bare = min(bare, time.perf_counter() - t0)
        t0 = time.perf_counter()
        result = extract(path, cfg)
        full = min(full, time.perf_counter() - t0)
    return frames, bare, full, result


def main() -> None:
    import open3d  # noqa: F401  (imports are not per-frame work: keep them out of both timings)
    import PIL.Image  # noqa: F401
    import rosbags.highlevel  # noqa: F401
    import scipy.spatial  # noqa: F401

    from tsreg_cli.models.extract_config import CameraTopics, Topics
    from tsreg_cli.sample import CONFIGS, knot, sensor_frames, write_recording
    from tsreg_cli.sample.messages import ImageOptions

    plan = knot("train", transport=72, rest=3)
    frames_of = list(sensor_frames(plan, 1))
    compressed = CONFIGS["rope_knot"].model_copy(update={"topics": Topics(cameras=[CameraTopics(
        colour="/camera/rgb/image_color/compressed",
        depth="/camera/depth_registered/image_raw/compressedDepth")])})  # fmt: skip
    runs = [("raw rgb8 + 16UC1", ImageOptions(), CONFIGS["rope_knot"]),
            ("JPEG + compressedDepth PNG", ImageOptions(colour="jpeg", depth="compressedDepth"),
             compressed)]  # fmt: skip
    print(
        "`tsreg extract` with tracking on against rosbags' read + decode of the same recording "
        "(`benchmarks/bench_extract.py`), best of three alternating runs each.\n"
    )
    print("| recording | threads | frames (n) | tracked (n) | rosbags read + decode (frames/s) | "
          "extract (frames/s) | extract / decode time (x) | aim >= 60 frames/s |")  # fmt: skip
    print("| :--- | :--- | ---: | ---: | ---: | ---: | ---: | :--- |")
    with tempfile.TemporaryDirectory() as tmp:
        for name, images, cfg in runs:
            path = Path(tmp) / name.split()[0]
            write_recording(path, "ros2-mcap", frames_of, plan.camera, images)
            with single_core() as threads, window() as load:
                frames, bare, full, result = _timed(path, cfg)
            rate = frames / full
            print(f"| {name}, 640 x 480, ROS 2 mcap | {threads} | {frames} | "
                  f"{result.tracked_frames} | {frames / bare:.1f} | {rate:.1f} | "
                  f"{full / bare:.2f} | {verdict(rate >= AIM, load[0])} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
