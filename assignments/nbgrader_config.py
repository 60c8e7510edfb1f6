# nbgrader's settings for the graded sheets, read by every nbgrader command
# run in this folder (the course directory) and, on the class hub, by the
# teacher's formgrader (deploy/one-machine/grading/teacher/nbgrader_config.py).
c = get_config()  # noqa: F821 - provided by nbgrader when it loads this file

c.CourseDirectory.course_id = "splinekit"
# The students' answer cells keep the lesson's own lines (`answer = ...`,
# the self-check call): the solution between the markers is removed and
# nothing put in its place.
c.ClearSolutions.code_stub = {"python": ""}
c.ClearSolutions.text_stub = "Your answer here (double-click to write)."
