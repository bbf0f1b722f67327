"""The studies of Englsberger et al., BID 3D running (Figs. 7-12, Sec. IV), one per module."""
