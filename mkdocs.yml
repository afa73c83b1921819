site_name: acdm
site_description: Algebraic Configuration Description Method for modular robots
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            extensions: [docs/hooks/sphinx_roles.py:SphinxRoles]
            docstring_style: google
            show_source: false
            show_root_heading: true
            heading_level: 3
            merge_init_into_class: true
nav:
  - Home: index.md
  - The language: language.md
  - Modules:
      - Modules and the catalog: catalog.md
      - Surfaces: surfaces.md
      - Real module sets: module-sets.md
  - Robot files: robot-files.md
  - Kinematics:
      - From expression to model: model.md
      - The symbolic model: symbolic.md
      - Jacobians, singularities, IK: ik.md
      - Parallel and hybrid robots: parallel.md
      - Closed chains in depth: closed-chains.md
  - Joint level and motion:
      - Joints and simulation: dynamics.md
      - Paths, timing and task costs: planning.md
  - Interoperability: interop.md
  - Pictures: pictures.md
  - Web configurator: web.md
  - CoBRA tasks and solutions: tasks.md
  - Design search: design.md
  - Reconfiguration: reconfiguration.md
  - Command line: cli.md
  - Hostile input: input-safety.md
  - Performance: performance.md
  - Architecture: architecture.md
  - Development: development.md
  - API reference: api.md
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
