site_name: adaptfuzz
site_description: Lyapunov-based adaptive fuzzy control with a Rust core (Chaoui & Gualous)
docs_dir: docs
site_dir: site
strict: true

# The built-in Read the Docs theme: a sidebar with the pages and the current page's sections, search, no dependency
# beyond mkdocs itself; css/extra.css widens the text column and indents the API reference's members.
theme:
  name: readthedocs
  navigation_depth: 3
  highlightjs: true
extra_css:
  - css/extra.css

nav:
  - Home: index.md
  - Examples: examples.md
  - The paper experiment: paper-experiment.md
  - Theory: theory.md
  - Fuzzy systems: fuzzy.md
  - Test bench: testbench.md
  - Embedded C: export.md
  - Monte Carlo: montecarlo.md
  - The field's benchmark: benchmark.md
  - Studies at scale: scale.md
  - Many runs at once: ensemble.md
  - Interop: interop.md
  - Tuning: tuning.md
  - Live app: app.md
  - Errors and limits: errors-and-limits.md
  - File reference:
      - Experiment file: reference/experiment-file.md
      - Study file: reference/study-file.md
      - Editor support: reference/editor.md
  - Architecture: architecture.md
  - API reference:
      - adaptfuzz: reference/adaptfuzz.md
      - adaptfuzz.errors: reference/errors.md
      - adaptfuzz.design: reference/design.md
      - adaptfuzz.metrics: reference/metrics.md
      - adaptfuzz.io: reference/io.md
      - adaptfuzz.fit: reference/fit.md
      - adaptfuzz.studies.tune: reference/tune.md
      - adaptfuzz.fuzzy: reference/fuzzy.md
      - adaptfuzz.plants: reference/plants.md
      - adaptfuzz.controllers: reference/controllers.md
      - adaptfuzz.signals: reference/signals.md
      - adaptfuzz.config: reference/config.md
      - adaptfuzz.studies: reference/studies.md
      - adaptfuzz.analysis: reference/analysis.md
      - adaptfuzz.export: reference/export.md
      - adaptfuzz.plotting: reference/plotting.md

# gamma_sweep.json sits beside the page that quotes it and is published as a file.
not_in_nav: |
  /gamma_sweep.json
  /benchmark_table.csv

markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # griffe reads the package from the source tree, not from an installed copy, and does not import it
          # (allow_inspection: false): the classes of the compiled extension adaptfuzz._core (re-exported by
          # plants, controllers, signals, fuzzy) come from its stub, python/adaptfuzz/_core.pyi, with the stub's
          # numpydoc docstrings (parameters with units); the site builds the same with or without the extension
          # built. Their pages name each class, so a class missing from the stub fails the build instead of
          # leaving a page empty.
          paths: [python]
          options:
            allow_inspection: false
            docstring_style: numpy
            docstring_section_style: table
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_if_no_docstring: true
            heading_level: 2
