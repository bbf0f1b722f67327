"""Reproduce both papers into one static report (``runlab reproduce``).

>>> from runlab.reproduce import reproduce
>>> report = reproduce("results", fast=True)          # doctest: +SKIP
>>> report.index                                      # results/report/index.html

See :mod:`runlab.reproduce.run` for the flow, :mod:`runlab.reproduce.studies_s1` and
:mod:`runlab.reproduce.studies_s2` for what each study runs and how it is judged.
"""

from runlab.reproduce.run import NAMES, STUDIES, Report, reproduce

__all__ = ["NAMES", "STUDIES", "Report", "reproduce"]
