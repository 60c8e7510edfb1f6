# nbgrader for a student's server on the class hub: the exchange the teacher
# releases into and collects from, and the course. The hub sets both
# (deploy/one-machine/jupyterhub_config.py); students get the assignment list
# only (jupyter_server_config.json, labconfig/page_config.json beside this).
import os

c = get_config()  # noqa: F821 - provided by nbgrader when it loads this file

c.Exchange.root = os.environ["SPLINEKIT_EXCHANGE"]
c.CourseDirectory.course_id = os.environ.get("SPLINEKIT_COURSE", "splinekit")
# a submission carries the student's name on the hub: by default nbgrader
# takes the unix user's, which on the local spawner is the same for everyone
c.CourseDirectory.student_id = os.environ.get("JUPYTERHUB_USER", "*")
