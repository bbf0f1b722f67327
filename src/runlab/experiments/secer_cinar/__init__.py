"""The studies of Secer & Cinar (the SLIP transient, Figs. 4-5, trunk control on/off)."""
