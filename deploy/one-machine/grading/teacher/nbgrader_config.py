# nbgrader for a teacher's server on the class hub: the same exchange and
# course as the students', and the teacher's course directory ~/course (made
# from the lessons' assignments/ at the first start, see singleuser), whose
# own nbgrader_config.py (how sheets are generated) is read too.
import os

c = get_config()  # noqa: F821 - provided by nbgrader when it loads this file

c.Exchange.root = os.environ["SPLINEKIT_EXCHANGE"]
course = os.path.join(os.path.expanduser("~"), "course")
course_config = os.path.join(course, "nbgrader_config.py")
if os.path.exists(course_config):
    load_subconfig(course_config)  # noqa: F821 - provided by the config loader
c.CourseDirectory.root = course
c.CourseDirectory.course_id = os.environ.get("SPLINEKIT_COURSE", "splinekit")
