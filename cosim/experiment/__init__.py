"""One run: its configuration, scene, step loop and what it writes."""
