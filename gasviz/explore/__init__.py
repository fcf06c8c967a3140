"""Exploring a scene in a notebook (needs the notebook extra):

    from gasviz.explore import Explorer
    Explorer("crater", n=800)      # a control per parameter, Run, the viewer below

`explorer` is the app (a scene's parameters as widgets, the viewer inline, a
picked disc's story); `controls` makes its widgets, `logs` keeps its runs,
`pictures` draws its panel, `live` holds the controls of a run going on and
`scan` the crater's scan.
"""

from .explorer import Explorer
from .scan import CraterScan

__all__ = ["CraterScan", "Explorer"]
