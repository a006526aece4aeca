"""
``skate tune``: a CMA-ES search of the gait and balance parameters for speed.

:mod:`~skate_ros.tune.space` says which parameters are searched over which ranges,
:mod:`~skate_ros.tune.evaluate` runs one seeded skating run of a changed configuration (in
this process, on local worker processes or on a Ray cluster), :mod:`~skate_ros.tune.study`
runs the search and keeps its record (``evaluations.csv``, ``best.yaml``), and
:mod:`~skate_ros.tune.command` is the ``skate tune`` command line. ``docs/tune.md`` says
how to use it.
"""
