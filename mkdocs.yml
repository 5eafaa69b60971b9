site_name: tsreg
site_description: >-
  Teach a dual-arm FANUC robot rope and cloth manipulation from one demonstration, by
  tangent-space point set registration.
docs_dir: docs
# `make docs` builds the site into $(OUT)/site (out/site): nothing of it is tracked.
site_dir: out/site
strict: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

nav:
  - Home: index.md
  - Install: install.md
  - Your own data:
      - Recordings, topics and markers: own-data.md
      - The extract configuration: extract-config.md
      - The shipped recordings: sample-data.md
  - The files between stages: formats.md
  - The stages:
      - The pipeline: stages/index.md
      - 1 extract: stages/extract.md
      - 2 tangent: stages/tangent.md
      - 3 register: stages/register.md
      - 4 warp: stages/warp.md
      - Every stage at once (tsreg run): stages/run.md
  - The cell and the programs:
      - 5 plan (the cell, the .LS programs): cell.md
      - 6 simulate (the playback check): playback.md
  - The experiments against the paper: experiments.md
  - Reports, batch and export: batch-export.md
  - Errors and exit codes: errors.md
  - Benchmarks: benchmarks.md
  - Measured results:
      - The experiments: results/experiments.md
      - Cloth folding: results/fold.md
      - Extraction accuracy: results/extraction.md
      - Benchmarks: results/benchmarks.md
      - The bend study: bend_study.md
  - Development: development.md
