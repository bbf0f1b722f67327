"""Matplotlib figures and animations (never imported by models or controllers)."""
