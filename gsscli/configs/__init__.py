"""Configs: the pydantic models, the guarded YAML reader, references, kinds, situations."""
