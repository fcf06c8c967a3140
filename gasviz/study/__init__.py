"""The study: the four problems run as ensembles over seeds and turned into
figures, tables, scans and trade-offs. Analysis only; the dynamics are the
engine's (`sim`) and the scenes' (`gasviz.scenes`).

- runs: one measured run of a scene, a plain function of plain arguments
- ensemble: many such runs in parallel (local processes or a Dask cluster)
- statistics: means and spreads over seeds, groups of runs, line fits
- tables, plots: the files (CSV and Markdown; PNG, PDF and a JSON caption)
- figures: `gasviz figures`, the study's figures and tables
- scan: `gasviz scan crater`, the crater against one projectile parameter
- tradeoff: `gasviz tradeoff`, wall time against accuracy for each knob
"""
