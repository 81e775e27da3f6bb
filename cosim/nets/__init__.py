"""Offline network builders: track specs to SUMO nets, the OSM-format highways (`cosim nets`)."""
