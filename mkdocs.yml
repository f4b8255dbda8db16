site_name: simplehands
site_description: Design, analyse and simulate simple robot hands; localize grasped objects from finger encoders.
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - attr_list
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - mkdocs-click

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: false
            show_submodules: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2

nav:
  - Home: index.md
  - Guide:
      - Stability (Sec. 2): guide/stability.md
      - Objects and poses: guide/objects.md
      - Simulation: guide/simulation.md
      - Grasp tables (Sec. 3.1): guide/tables.md
      - Localization (Sec. 3.3): guide/localization.md
      - Bin picking (Sec. 1.1): guide/binpick.md
      - Section 3 (Barrett hand, mug): guide/section3.md
      - Hand design study: guide/design.md
      - Performance: guide/performance.md
      - Reliability: guide/reliability.md
      - Reproducing the paper: guide/reproduce.md
      - Command line: guide/cli.md
      - Development: guide/development.md
  - Architecture: architecture.md
  - Conventions: conventions.md
  - Derivations:
      - derivations/index.md
      - Sphere: derivations/sphere.md
      - Disk and four-spring hand: derivations/disk-four-spring.md
      - Prism: derivations/prism.md
      - Objects: derivations/objects.md
      - Simulation: derivations/sim.md
      - Capture: derivations/capture.md
      - Localizer speed: derivations/localize-perf.md
      - Bin picking: derivations/binpick.md
      - Barrett refinement: derivations/barrett-refine.md
      - Contacts: derivations/contacts.md
  - Reference:
      - reference/index.md
      - geometry: reference/geometry.md
      - hands: reference/hands.md
      - stability: reference/stability.md
      - sim: reference/sim.md
      - tables: reference/tables.md
      - localize: reference/localize.md
      - plots: reference/plots.md
      - tasks: reference/tasks.md
      - Command line: reference/cli.md
  - Results:
      - results/index.md
      - bench_bin_table: results/bench_bin_table.md
      - bench_startup: results/bench_startup.md
      - bench_overhead: results/bench_overhead.md
      - bench_phases: results/bench_phases.md
      - bench_scaling: results/bench_scaling.md
      - bench_mesh: results/bench_mesh.md
      - bench_mug_decomposition: results/bench_mug_decomposition.md
      - bench_settle_timeouts: results/bench_settle_timeouts.md
      - bench_solver: results/bench_solver.md
      - bench_grasp_variants: results/bench_grasp_variants.md
      - bench_drop_rest: results/bench_drop_rest.md
      - generality: results/generality.md
      - Benchmarks (pasted): results/benchmarks.md
