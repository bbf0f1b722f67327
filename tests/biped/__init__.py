"""Tests of the full-order planar biped (issue 3, section 6).

A package, so that its module names (``test_model`` ...) cannot clash with those of other
test folders, and so that the hand-written reference model can be imported relatively.
"""
