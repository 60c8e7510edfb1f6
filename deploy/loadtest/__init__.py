"""The classroom load test: the one-machine hub (``deploy/one-machine``)
under a whole class at once.

    python -m deploy.loadtest --sizes 1,4,8      # the sizing table of deploy/README.md
    python -m pytest -m classroom                # its checks (deploy/loadtest/tests)

- :mod:`.classroom`: the run (students log in, run lesson 05, drag at once),
  its table and sizing rule;
- :mod:`.hub`: the hub started as a teacher starts it, stopped with every
  process group it started;
- :mod:`.student`: what each student measures;
- :mod:`.kernel_student`: a student whose page is Python, on
  :mod:`.kernel_page` (the kernel's websocket) and :mod:`.figure_page`
  (what the live figure's page sends);
- :mod:`.browser_student`: a student in headless Chromium.
"""
