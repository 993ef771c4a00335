site_name: pushlab
site_description: Planar pushing with a physics-based model - predict, plan, and close the loop
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.arithmatex:
      generic: true
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            show_if_no_docstring: false
            filters: ["!^_"]
validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
nav:
  - Home: index.md
  - Quick start: quickstart.md
  - Concepts: concepts.md
  - Models: models.md
  - Guides:
      - Your own shape: guides/shape.md
      - Your own goal: guides/goal.md
      - Fitting an object from pushes: guides/fitting.md
      - The loop that learns: guides/filter.md
      - A campaign, on one machine or a Dask cluster: guides/campaign.md
      - Your own robot and tracker: guides/robot.md
      - The Panda arm: panda.md
      - Gymnasium environments: guides/gym.md
      - Loading results (pandas): guides/results.md
      - A ROS robot (rosbridge) and Foxglove: guides/ros.md
  - Beyond the thesis:
      - Continuous control: control.md
      - Obstacles and walls: obstacles.md
      - Limits and reliability: limits.md
      - Simulators against real pushes: simulators.md
  - Examples: examples.md
  - Command line: commands.md
  - Results:
      - Chapter 4 reproduced: results/chapter4.md
      - Any shape, a goal that turns: results/turn.md
      - The loop that learns: results/filter.md
      - Real pushes: results/real-pushes.md
      - The tracker's error per shape: results/tracker.md
      - Speed: results/speed.md
  - API reference:
      - Vocabulary: reference/vocabulary.md
      - Models: reference/models.md
      - Perception: reference/perception.md
      - World: reference/world.md
      - Estimation: reference/estimation.md
      - Planning: reference/planning.md
      - Control: reference/control.md
      - Real data: reference/realdata.md
      - Experiments: reference/experiments.md
      - Results: reference/results.md
      - The results schema: reference/schema.md
      - Gymnasium: reference/gym.md
  - Changelog: changelog.md
