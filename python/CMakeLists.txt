# The Python module wheeltrack (python/wheeltrack/), over wheeltrack_cli. Filled in by the
# Python issue (17).
