"""One module per file format; :mod:`.builtin` registers them (see :mod:`igpath.io.registry`)."""
