"""Makes ``tests/support`` (shared helpers and independent reference models) importable."""
