"""The class hub's deployment: ``one-machine/`` and ``kubernetes/`` (see
README.md); :mod:`deploy.loadtest` measures a class at once on it."""
