# Documentation site: .venv/bin/mkdocs build --strict (tests/integration/test_docs.py runs it).
# The tutorials are jupytext percent scripts (docs/tutorials/*.py); the hook renders each into a
# page, and the test executes them, so the build itself runs no analysis and stays fast.
# GEARPUMP_DOCS_EXECUTE=1 .venv/bin/mkdocs build --strict also executes them and shows their
# printed output and figures under each cell (about 11 s with warm caches): the site to publish.
site_name: gearpump
site_description: Open-source workbench for the performance of external gear pumps
docs_dir: docs
strict: true

theme:
  name: material
  font: false   # no web fonts from a font CDN: the system fonts, offline
  features:
    - navigation.sections
    - content.code.copy

hooks:
  - docs/tutorials/_percent_pages.py
  - docs/api/_sphinx_roles.py
  - docs/assets/_offline_math.py

exclude_docs: |
  tutorials/_*.py
  api/_*.py
  assets/_*.py

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences

# MathJax is served from the site (docs/assets/_offline_math.py adds it from the
# django-static-mathjax package): the built docs render math with no network
extra_javascript:
  - assets/mathjax/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]

nav:
  - Home: index.md
  - Tutorials:
      - Geometry of a new pump: tutorials/geometry_new_pump.md
      - Chapter 2 sweep, modes and Campbell: tutorials/ch2_sweep_campbell.md
      - LP point, loads and micromotion: tutorials/lp_loads_micromotion.md
      - Clearance study with pump.replace: tutorials/clearance_study.md
      - Cavitation detection from measurement files: tutorials/cavitation_detection.md
      - A study at scale (Monte Carlo, store, resume): tutorials/study_at_scale.md
  - Theory:
      - The pump file: pump-file.md
      - Gear-pair geometry: geometry.md
      - Kinematics: kinematics.md
      - Dynamics: dynamics.md
      - Oil properties and flow laws: fluid.md
      - Branch laws of the LP network: flow-laws.md
      - Lumped-parameter fluid model: lp-model.md
      - Cavitation and aeration: cavitation.md
      - "Cavitation: bulk-modulus reference points": _bulk_modulus_reference.md
      - Cavitation detection from measurements: cavitation-detection.md
      - "Cavitation detection: the synthetic campaign": _synthetic_campaign_model.md
      - Volumetric efficiency and loss budget: efficiency.md
      - Journal bearings: bearings.md
      - Pressure loads: loads.md
      - Shaft torque and efficiency maps: torque.md
      - Micromotion and validation: micromotion.md
      - Studies at scale: studies.md
      - The design explorer: explorer.md
      - "Studies: sampling and sensitivity notes": _study_sampling_notes.md
      - "Studies: optimisation notes": _study_optimisation_notes.md
      - The HTML report: report.md
      - Nomenclature: nomenclature.md
  - Engineering:
      - Robustness: robustness.md
      - Architecture: architecture.md
      - Fuzzing: fuzzing.md
  - API reference:
      - Functions (gearpump.api): api/functions.md
      - Results: api/results.md
      - Pump input: api/pump-input.md
      - Errors: api/errors.md
      - Studies: api/studies.md
      - Report: api/report.md
