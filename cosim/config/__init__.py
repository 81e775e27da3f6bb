"""Configuration machinery: strict YAML into frozen dataclasses, `--set`, the reference page."""
