"""Exploring a scene in a notebook (needs the notebook extra):

    from gasviz.explore import Explorer
    Explorer("crater", n=800)      # a control per parameter, Run, the viewer below

`explorer` is the app (a scene's parameters as widgets, the viewer inline, a
picked disc's story, the crater's scan); `live` the controls of a run going on.
"""

from .explorer import CraterScan, Explorer

__all__ = ["CraterScan", "Explorer"]
