# JupyterHub for a class on one machine: every student gets their own
# JupyterLab with splinekit and their own copy of the lessons.
#
# Start it with deploy/one-machine/start (see deploy/README.md). Every setting
# a course changes is an environment variable, read below with its default:
#
#   SPLINEKIT_HUB_IP, SPLINEKIT_HUB_PORT   where students connect ("" = all
#                                          interfaces; 8000)
#   SPLINEKIT_HUB_SSL_CERT, ..._SSL_KEY    serve https with this certificate
#   SPLINEKIT_HUB_STATE                    the hub's database, cookie secret,
#                                          passwords, and (local spawner) the
#                                          students' homes
#   SPLINEKIT_HUB_AUTH                     firstuse (default), native, or dummy
#                                          (tests only: any password; refused
#                                          unless the hub listens on 127.0.0.1)
#   SPLINEKIT_STUDENTS, SPLINEKIT_TEACHERS one user name a line
#   SPLINEKIT_HUB_SPAWNER                  systemd (default where systemd runs
#                                          and the hub is root) or local
#   SPLINEKIT_MEM_LIMIT, SPLINEKIT_CPU_LIMIT   per student (systemd enforces them)
#   SPLINEKIT_CULL_TIMEOUT                 stop a server idle this many seconds
#   SPLINEKIT_LESSONS_REPO, ..._BRANCH     the git repository the lessons are
#                                          pulled from (default: this clone)
#   SPLINEKIT_EXCHANGE                     nbgrader's exchange folder, where sheets
#                                          are released and submitted (default:
#                                          the state folder's exchange/)
#   SPLINEKIT_COURSE                       nbgrader's course id (splinekit)
#   SPLINEKIT_GRADED_SHEETS                yes (default): students get nbgrader's
#                                          assignment list; no: nbgrader is left
#                                          off in the students' servers
#   SPLINEKIT_LESSONS_LANGUAGE             en (default) or de: the edition a
#                                          student's server opens (lessons/ or
#                                          lessons/de/); setup with the same
#                                          setting installs JupyterLab in German
#
# Graded sheets (nbgrader): teachers get the formgrader and the course
# directory ~/course, students the assignment list only (the settings per
# role are in grading/teacher, grading/student, and grading/off for
# students when the class uses no graded sheets).
#
# Lessons: at every start of a student's server, nbgitpuller pulls the
# repository into ~/splinekit. The first start clones it; later starts merge
# new commits in, keeping the student's own changes (nbgitpuller's rules:
# a file the student changed keeps the student's version where both changed,
# a file the student deleted comes back, a new upstream file that collides
# with a student's file of the same name renames the student's file).

import os
import pathlib
import shutil
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def setting(name, default=""):
    return os.environ.get(name, default).strip()


def names(path):
    """User names in a file, one a line; blank lines and # comments skipped."""
    if not path.exists():
        return set()
    found = set()
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            found.add(line.lower())
    return found


c = get_config()  # noqa: F821 - provided by JupyterHub when it loads this file

# -- where the hub listens ------------------------------------------------------
ip = setting("SPLINEKIT_HUB_IP")
port = int(setting("SPLINEKIT_HUB_PORT", "8000"))
cert, key = setting("SPLINEKIT_HUB_SSL_CERT"), setting("SPLINEKIT_HUB_SSL_KEY")
scheme = "https" if cert else "http"
c.JupyterHub.bind_url = f"{scheme}://{ip or '0.0.0.0'}:{port}"
if cert:
    c.JupyterHub.ssl_cert, c.JupyterHub.ssl_key = cert, key
# the hub's own API and the proxy's API stay on the loopback interface
c.JupyterHub.hub_bind_url = f"http://127.0.0.1:{int(setting('SPLINEKIT_HUB_API_PORT', '8081'))}"
c.ConfigurableHTTPProxy.api_url = (
    f"http://127.0.0.1:{int(setting('SPLINEKIT_PROXY_API_PORT', '8001'))}"
)

# configurable-http-proxy from npm, installed by deploy/one-machine/setup
proxy = HERE / "node" / "node_modules" / ".bin" / "configurable-http-proxy"
if proxy.exists():
    c.ConfigurableHTTPProxy.command = [str(proxy)]
elif not shutil.which("configurable-http-proxy"):
    sys.exit(
        "configurable-http-proxy not found: run deploy/one-machine/setup "
        "(npm install --prefix deploy/one-machine/node configurable-http-proxy@5)"
    )

# -- what the hub keeps ---------------------------------------------------------
state = pathlib.Path(setting("SPLINEKIT_HUB_STATE", str(HERE / "state"))).resolve()
state.mkdir(parents=True, exist_ok=True)
c.JupyterHub.db_url = f"sqlite:///{state / 'jupyterhub.sqlite'}"
c.JupyterHub.cookie_secret_file = str(state / "jupyterhub_cookie_secret")
c.JupyterHub.pid_file = str(state / "jupyterhub.pid")
c.ConfigurableHTTPProxy.pid_file = str(state / "jupyterhub-proxy.pid")

# -- who may log in -------------------------------------------------------------
students = names(pathlib.Path(setting("SPLINEKIT_STUDENTS", str(HERE / "students.txt"))))
teachers = names(pathlib.Path(setting("SPLINEKIT_TEACHERS", str(HERE / "teachers.txt"))))
auth = setting("SPLINEKIT_HUB_AUTH", "firstuse")
if auth == "firstuse":
    # each listed student chooses a password at the first login; nobody else gets in
    if not students | teachers:
        sys.exit(
            f"no class list: put the students' user names into {HERE / 'students.txt'} "
            f"(and the teachers' into {HERE / 'teachers.txt'}), one a line"
        )
    c.JupyterHub.authenticator_class = "firstuseauthenticator.FirstUseAuthenticator"
    c.FirstUseAuthenticator.dbm_path = str(state / "passwords.dbm")
    c.FirstUseAuthenticator.create_users = False
    c.FirstUseAuthenticator.min_password_length = 8
    c.Authenticator.allowed_users = students | teachers
elif auth == "native":
    # students sign up at /hub/signup; a teacher approves them at /hub/authorize
    c.JupyterHub.authenticator_class = "nativeauthenticator.NativeAuthenticator"
    c.NativeAuthenticator.open_signup = False
    c.NativeAuthenticator.minimum_password_length = 8
    c.Authenticator.allow_all = True  # everyone a teacher has approved
elif auth == "dummy":
    if ip != "127.0.0.1":
        sys.exit("SPLINEKIT_HUB_AUTH=dummy takes any password; only on SPLINEKIT_HUB_IP=127.0.0.1")
    c.JupyterHub.authenticator_class = "dummy"
    c.Authenticator.allow_all = True
else:
    sys.exit(f"SPLINEKIT_HUB_AUTH must be firstuse, native or dummy, got {auth!r}")
c.Authenticator.admin_users = teachers

# -- graded sheets (nbgrader) -------------------------------------------------------
# one exchange folder for the class, writable by everyone as nbgrader wants it
exchange = pathlib.Path(setting("SPLINEKIT_EXCHANGE", str(state / "exchange"))).resolve()
exchange.mkdir(parents=True, exist_ok=True)
if exchange.stat().st_uid == os.geteuid():
    exchange.chmod(0o777)
course_id = setting("SPLINEKIT_COURSE", "splinekit")
graded_sheets = setting("SPLINEKIT_GRADED_SHEETS", "yes")
if graded_sheets not in ("yes", "no"):
    sys.exit(f"SPLINEKIT_GRADED_SHEETS must be yes or no, got {graded_sheets!r}")


def role(spawner):
    """teacher (teachers.txt) or student."""
    return "teacher" if spawner.user.name in teachers else "student"


def grading_settings(spawner):
    """The folder of nbgrader settings a server gets: the teacher's, the
    student's (the assignment list), or none of nbgrader (off)."""
    if role(spawner) == "student" and graded_sheets == "no":
        return str(HERE / "grading" / "off")
    return str(HERE / "grading" / role(spawner))


# -- each student's server ------------------------------------------------------
spawner = setting("SPLINEKIT_HUB_SPAWNER")
if not spawner:
    systemd = pathlib.Path("/run/systemd/system").is_dir() and os.geteuid() == 0
    spawner = "systemd" if systemd else "local"

mem_limit = setting("SPLINEKIT_MEM_LIMIT", "1G")
cpu_limit = float(setting("SPLINEKIT_CPU_LIMIT", "1.0"))
c.Spawner.mem_limit = mem_limit
c.Spawner.cpu_limit = cpu_limit

server_args = []
if spawner == "systemd":
    # one transient systemd unit per student: MemoryMax= and CPUQuota= enforce
    # mem_limit and cpu_limit; DynamicUser= gives each student a unix user of
    # their own and a persistent home /var/lib/<name> without creating accounts
    c.JupyterHub.spawner_class = "systemdspawner.SystemdSpawner"
    c.SystemdSpawner.dynamic_users = True
    c.SystemdSpawner.isolate_tmp = True
    c.SystemdSpawner.disable_user_sudo = True
    # a dynamic user sees the file system read-only but for its home: nbgrader's
    # exchange must stay writable for release, submit and collect
    c.SystemdSpawner.readwrite_paths = [str(exchange)]
elif spawner == "local":
    # all servers run as the hub's own unix user, each in its own home; no
    # isolation between students, and mem_limit/cpu_limit are only passed on
    # as MEM_LIMIT/CPU_LIMIT (shown, not enforced). For a small trusted group
    # and for the load test; use systemd on a shared server.
    c.JupyterHub.spawner_class = "simple"
    c.SimpleLocalProcessSpawner.home_dir_template = str(state / "homes" / "{username}")
    if os.geteuid() == 0:  # a hub run as root (a container) runs the servers as root too
        server_args.append("--ServerApp.allow_root=True")
else:
    sys.exit(f"SPLINEKIT_HUB_SPAWNER must be systemd or local, got {spawner!r}")

lessons_repo = setting("SPLINEKIT_LESSONS_REPO", ROOT.as_uri())
lessons_branch = setting("SPLINEKIT_LESSONS_BRANCH")
if not lessons_branch and lessons_repo.startswith("file://"):
    head = subprocess.run(
        ["git", "-C", lessons_repo[len("file://"):], "symbolic-ref", "--short", "HEAD"],
        capture_output=True, text=True, check=False,
    )
    lessons_branch = head.stdout.strip()
lessons_branch = lessons_branch or "main"

c.Spawner.cmd = [str(HERE / "singleuser")]
# the edition a student meets first; both stay in ~/splinekit/lessons
editions = {"en": "lessons", "de": "lessons/de"}
language = setting("SPLINEKIT_LESSONS_LANGUAGE", "en")
if language not in editions:
    sys.exit(f"SPLINEKIT_LESSONS_LANGUAGE must be en or de, got {language!r}")
c.Spawner.default_url = f"/lab/tree/splinekit/{editions[language]}/00_start_here.ipynb"
c.Spawner.environment = {
    "SPLINEKIT_PYTHON": sys.executable,
    "SPLINEKIT_LESSONS_REPO": lessons_repo,
    "SPLINEKIT_LESSONS_BRANCH": lessons_branch,
    # a student's unix user (systemd) may differ from the owner of this clone
    "GIT_CONFIG_COUNT": "1",
    "GIT_CONFIG_KEY_0": "safe.directory",
    "GIT_CONFIG_VALUE_0": "*",
    # nbgrader: the settings of the role (formgrader or assignment list only)
    "SPLINEKIT_ROLE": role,
    "JUPYTER_CONFIG_PATH": grading_settings,
    "SPLINEKIT_EXCHANGE": str(exchange),
    "SPLINEKIT_COURSE": course_id,
}
c.Spawner.args = [
    *server_args,
    # a kernel left idle (another lesson opened, tab closed) gives its memory back
    "--MappingKernelManager.cull_idle_timeout=1200",
    "--MappingKernelManager.cull_interval=120",
    "--LabApp.news_url=None",
    "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
]
# a lesson link (/hub/user-redirect/lab/tree/splinekit/lessons/05_bspline.ipynb)
# starts the student's server if it is not running, instead of asking
c.JupyterHub.implicit_spawn_seconds = 1
# the first start clones the lessons; a full room starts at the same minute
c.Spawner.start_timeout = 180
c.Spawner.http_timeout = 120

# -- a restart of the hub during class ----------------------------------------------
# the students' servers (and their kernels, with the state of their figures)
# keep running while the hub stops and starts again (an update, a crash, a
# reboot of the hub alone): their open pages reconnect once it answers. To
# end the class, stop the servers first (/hub/admin: "Stop All"), then the hub.
c.JupyterHub.cleanup_servers = False

# -- idle servers are stopped ---------------------------------------------------
cull_timeout = int(setting("SPLINEKIT_CULL_TIMEOUT", "3600"))
c.JupyterHub.services = [
    {
        "name": "idle-culler",
        "command": [
            sys.executable, "-m", "jupyterhub_idle_culler",
            f"--timeout={cull_timeout}", f"--cull-every={max(30, cull_timeout // 6)}",
        ],
    }
]
c.JupyterHub.load_roles = [
    {
        "name": "idle-culler",
        "scopes": ["list:users", "read:users:activity", "read:servers", "delete:servers"],
        "services": ["idle-culler"],
    }
]
