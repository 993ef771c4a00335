"""Chapter 4 reproduced: campaign configuration, trials, result store, runner, tables, figures, report."""
