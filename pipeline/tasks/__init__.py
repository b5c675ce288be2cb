"""Task kinds, one module each (see pipeline.tasks.registry)."""
