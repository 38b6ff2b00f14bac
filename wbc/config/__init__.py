"""Validated configuration: YAML files parsed into pydantic models."""

from wbc.config.loader import load_yaml, validate

__all__ = ["load_yaml", "validate"]
