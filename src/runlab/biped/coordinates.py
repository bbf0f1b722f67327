"""The biped's generalised coordinates ``q = [x, y, th, a1, b1, a2, b2]`` (indices).

See :mod:`runlab.biped.model` for their meaning; kept in a module of their own so that code
which only indexes states (summaries, plots) needs no Pinocchio.
"""

NQ = 7
# Indices into q.
X, Y, TH, A1, B1, A2, B2 = range(NQ)
LEG_JOINTS = ((A1, B1), (A2, B2))
