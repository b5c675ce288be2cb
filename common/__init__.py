"""The bottom layer every other one imports: the plug-in registry and the strict schema base."""
