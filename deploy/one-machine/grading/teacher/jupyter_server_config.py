# A teacher's server on the class hub: every nbgrader extension as installed
# (the formgrader, the course list, create and validate assignment, the
# assignment list), and the formgrader's panel in JupyterLab.
#
# The formgrader panel is an iframe of the teacher's own server; JupyterHub
# forbids any framing of a user's server (frame-ancestors 'none') unless the
# server says otherwise. Here it allows frames from the hub's own address.
# That lets a page served from the hub frame the teacher's server, which is
# what JupyterHub guards against: on this hub the teacher already runs the
# students' code (autograding executes each submission as the teacher), so
# grade from a teacher account, and open no student's files in it.
c = get_config()  # noqa: F821 - provided by Jupyter Server when it loads this file

c.ServerApp.tornado_settings = {
    "headers": {"Content-Security-Policy": "frame-ancestors 'self'"},
}
