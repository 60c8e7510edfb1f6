"""The class configurations in deploy/: they load, say what the guide says,
and keep a student's work when the lessons are updated.

Nothing here starts a hub (that is the ``classroom`` load test); the
one-machine configuration is loaded the way JupyterHub loads it (traitlets'
Python config loader) in a subprocess with the environment a teacher sets.
"""

from __future__ import annotations

import json
import os
import pathlib
import re
import shutil
import stat
import subprocess
import sys
import textwrap

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
ONE_MACHINE = ROOT / "deploy" / "one-machine"
KUBERNETES = ROOT / "deploy" / "kubernetes"

_LOAD = textwrap.dedent("""
    import json, sys
    from traitlets.config.loader import PyFileConfigLoader
    config = PyFileConfigLoader(sys.argv[1]).load_config()
    def plain(value):
        if isinstance(value, (set, frozenset)):
            return sorted(value)
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        return value if isinstance(value, (str, int, float, bool, type(None))) else repr(value)
    print(json.dumps({section: plain(dict(values)) for section, values in config.items()}))
""")


#: configurable-http-proxy as deploy/one-machine/setup installs it
PROXY = ONE_MACHINE / "node" / "node_modules" / ".bin" / "configurable-http-proxy"


def load_one_machine(tmp_path: pathlib.Path, proxy: bool = True,
                     **env: str) -> subprocess.CompletedProcess:
    """Load the one-machine configuration as JupyterHub does. The proxy is
    only looked for by the configuration, never started: where setup has not
    installed it, ``proxy=True`` puts a stand-in on the PATH."""
    environment = {k: v for k, v in os.environ.items() if not k.startswith("SPLINEKIT_")}
    environment.update(SPLINEKIT_HUB_STATE=str(tmp_path / "state"), **env)
    if proxy and not PROXY.exists() and not shutil.which("configurable-http-proxy"):
        stand_in = tmp_path / "bin" / "configurable-http-proxy"
        stand_in.parent.mkdir(exist_ok=True)
        stand_in.write_text("#!/bin/sh\nexit 1\n")
        stand_in.chmod(0o755)
        environment["PATH"] = f"{stand_in.parent}{os.pathsep}{environment.get('PATH', '')}"
    return subprocess.run(
        [sys.executable, "-c", _LOAD, str(ONE_MACHINE / "jupyterhub_config.py")],
        env=environment, capture_output=True, text=True, timeout=60,
    )


def test_course_login_is_first_use_for_the_class_list_with_teachers_as_admins(tmp_path):
    students, teachers = tmp_path / "students.txt", tmp_path / "teachers.txt"
    students.write_text("# lab group A\nAda\nalan\n\n")
    teachers.write_text("grace\n")
    done = load_one_machine(tmp_path, SPLINEKIT_STUDENTS=str(students),
                            SPLINEKIT_TEACHERS=str(teachers), SPLINEKIT_HUB_SPAWNER="local")
    assert done.returncode == 0, done.stderr
    config = json.loads(done.stdout)
    assert config["JupyterHub"]["authenticator_class"].endswith("FirstUseAuthenticator")
    assert config["FirstUseAuthenticator"]["create_users"] is False
    assert config["Authenticator"]["allowed_users"] == ["ada", "alan", "grace"]
    assert config["Authenticator"]["admin_users"] == ["grace"]
    assert config["JupyterHub"]["bind_url"] == "http://0.0.0.0:8000"
    # the hub's and the proxy's own APIs stay on the loopback interface
    assert config["JupyterHub"]["hub_bind_url"].startswith("http://127.0.0.1:")
    assert config["ConfigurableHTTPProxy"]["api_url"].startswith("http://127.0.0.1:")


def test_without_a_class_list_the_hub_refuses_to_start_and_says_where_it_goes(tmp_path):
    done = load_one_machine(tmp_path, SPLINEKIT_STUDENTS=str(tmp_path / "none.txt"),
                            SPLINEKIT_TEACHERS=str(tmp_path / "none.txt"))
    assert done.returncode != 0
    assert "students.txt" in done.stderr


def test_dummy_login_only_on_the_loopback_interface(tmp_path):
    refused = load_one_machine(tmp_path, SPLINEKIT_HUB_AUTH="dummy")
    assert refused.returncode != 0 and "127.0.0.1" in refused.stderr
    allowed = load_one_machine(tmp_path, SPLINEKIT_HUB_AUTH="dummy", SPLINEKIT_HUB_IP="127.0.0.1",
                               SPLINEKIT_HUB_SPAWNER="local")
    assert allowed.returncode == 0, allowed.stderr
    assert json.loads(allowed.stdout)["JupyterHub"]["authenticator_class"] == "dummy"


def test_unknown_settings_are_refused_by_name(tmp_path):
    for name, value in [("SPLINEKIT_HUB_AUTH", "ldap"), ("SPLINEKIT_HUB_SPAWNER", "docker"),
                        ("SPLINEKIT_GRADED_SHEETS", "maybe"),
                        ("SPLINEKIT_LESSONS_LANGUAGE", "fr")]:
        settings = {"SPLINEKIT_HUB_AUTH": "dummy", "SPLINEKIT_HUB_IP": "127.0.0.1", name: value}
        done = load_one_machine(tmp_path, **settings)
        assert done.returncode != 0
        assert name in done.stderr and value in done.stderr


@pytest.mark.parametrize(("language", "folder"), [(None, "lessons"), ("en", "lessons"),
                                                 ("de", "lessons/de")])
def test_a_students_server_opens_the_lessons_in_the_class_language(tmp_path, language, folder):
    settings = {"SPLINEKIT_LESSONS_LANGUAGE": language} if language else {}
    done = load_one_machine(tmp_path, SPLINEKIT_HUB_AUTH="dummy", SPLINEKIT_HUB_IP="127.0.0.1",
                            SPLINEKIT_HUB_SPAWNER="local", **settings)
    assert done.returncode == 0, done.stderr
    url = json.loads(done.stdout)["Spawner"]["default_url"]
    assert url == f"/lab/tree/splinekit/{folder}/00_start_here.ipynb"
    assert (ROOT / folder / "00_start_here.ipynb").exists()


def test_setup_in_german_installs_the_language_pack_and_sets_the_locale():
    """setup's German option: the pyproject extra it installs names the
    language pack, and the locale it writes is the pack's."""
    pyproject = (ROOT / "pyproject.toml").read_text()
    extra = re.search(r"^german-lab = \[(.*?)\]", pyproject, re.S | re.M)
    assert extra and '"jupyterlab-language-pack-de-DE' in extra.group(1)
    setup = (ONE_MACHINE / "setup").read_text()
    assert 'de) extras="classroom,german-lab"; locale="de_DE"' in setup
    assert '"@jupyterlab/translation-extension:plugin": {"locale": "$locale"}' in setup


@pytest.mark.parametrize("spawner", ["local", "systemd"])
def test_each_student_gets_limits_culling_and_the_lessons(tmp_path, spawner):
    done = load_one_machine(tmp_path, SPLINEKIT_HUB_AUTH="dummy", SPLINEKIT_HUB_IP="127.0.0.1",
                            SPLINEKIT_HUB_SPAWNER=spawner)
    assert done.returncode == 0, done.stderr
    config = json.loads(done.stdout)
    spawner_config = config["Spawner"]
    assert spawner_config["mem_limit"] == "1G" and spawner_config["cpu_limit"] == 1.0
    command = pathlib.Path(spawner_config["cmd"][0])
    assert command == ONE_MACHINE / "singleuser" and os.access(command, os.X_OK)
    assert spawner_config["environment"]["SPLINEKIT_LESSONS_REPO"] == ROOT.as_uri()
    assert spawner_config["environment"]["SPLINEKIT_LESSONS_BRANCH"]
    assert spawner_config["default_url"] == "/lab/tree/splinekit/lessons/00_start_here.ipynb"
    assert any("cull_idle_timeout" in arg for arg in spawner_config["args"])
    if spawner == "systemd":  # the spawner that enforces the limits
        assert config["JupyterHub"]["spawner_class"] == "systemdspawner.SystemdSpawner"
        assert config["SystemdSpawner"]["dynamic_users"] is True
    else:
        assert config["JupyterHub"]["spawner_class"] == "simple"
        assert config["SimpleLocalProcessSpawner"]["home_dir_template"].endswith("{username}")
    (culler,) = config["JupyterHub"]["services"]
    assert culler["command"][1:3] == ["-m", "jupyterhub_idle_culler"]
    assert "--timeout=3600" in culler["command"]
    (role,) = config["JupyterHub"]["load_roles"]
    assert role["services"] == ["idle-culler"]
    assert set(role["scopes"]) == {"list:users", "read:users:activity", "read:servers",
                                   "delete:servers"}


def _git(cwd: pathlib.Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-c", "user.name=teacher", "-c", "user.email=teacher@example.org", *args],
        cwd=cwd, check=True, capture_output=True, text=True, timeout=60,
    ).stdout


def _repository(folder: pathlib.Path, files: dict[str, str]) -> pathlib.Path:
    """A git repository (branch main) with ``files`` (path -> text) committed."""
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    _git(folder, "init", "-q", "-b", "main")
    _git(folder, "add", ".")
    _git(folder, "commit", "-q", "-m", "course")
    return folder


def _shim(tmp_path: pathlib.Path, echo: str) -> pathlib.Path:
    """A Python that runs everything but JupyterLab, and instead of it echoes ``echo``."""
    shim = tmp_path / "python"
    shim.write_text(f'#!/bin/sh\nif [ "$2" = "jupyterhub.singleuser" ]; then echo "{echo}"; '
                    f'exit 0; fi\nexec {sys.executable} "$@"\n')
    shim.chmod(shim.stat().st_mode | stat.S_IXUSR)
    return shim


def _start_server(home: pathlib.Path, repo: pathlib.Path, shim: pathlib.Path, **env: str) -> str:
    """Run deploy/one-machine/singleuser as the hub does, with a Python that
    pulls the lessons for real but only pretends to start JupyterLab."""
    environment = dict(os.environ, HOME=str(home), SPLINEKIT_PYTHON=str(shim),
                       SPLINEKIT_LESSONS_REPO=repo.as_uri(), SPLINEKIT_LESSONS_BRANCH="main",
                       **env)
    done = subprocess.run([str(ONE_MACHINE / "singleuser"), "--port=1"], env=environment,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_a_student_keeps_their_work_when_the_lessons_are_updated(tmp_path):
    upstream = _repository(tmp_path / "course",
                           {"lessons/05_bspline.ipynb": "line 1\nline 2\nline 3\n"})
    shim = _shim(tmp_path, "lab $3")
    home = tmp_path / "home"
    home.mkdir()

    assert _start_server(home, upstream, shim).strip() == "lab --port=1"
    lesson = home / "splinekit" / "lessons" / "05_bspline.ipynb"
    assert lesson.read_text() == "line 1\nline 2\nline 3\n"

    lesson.write_text("line 1\nline 2 as the student wrote it\nline 3\n")  # the student's work
    (upstream / "lessons" / "05_bspline.ipynb").write_text("line 1\nline 2 fixed\nline 3\n")
    (upstream / "lessons" / "06_physical_spline.ipynb").write_text("new lesson\n")
    _git(upstream, "add", ".")
    _git(upstream, "commit", "-q", "-m", "lesson 06, a fix in 05")

    _start_server(home, upstream, shim)  # the next start pulls the update
    assert lesson.read_text() == "line 1\nline 2 as the student wrote it\nline 3\n"
    assert (home / "splinekit" / "lessons" / "06_physical_spline.ipynb").read_text() == (
        "new lesson\n")
    # a lesson the student deleted comes back
    (home / "splinekit" / "lessons" / "06_physical_spline.ipynb").unlink()
    _start_server(home, upstream, shim)
    assert (home / "splinekit" / "lessons" / "06_physical_spline.ipynb").exists()


# -- Kubernetes: Zero to JupyterHub values ------------------------------------------
#: The value keys this configuration may use, as the chart's values schema
#: (jupyterhub/values.schema.yaml of Zero to JupyterHub, chart 4 and the 5.0
#: development line) documents them. ``*`` stands for any traitlets class
#: under hub.config and for free-form Kubernetes objects.
DOCUMENTED = {
    "hub.config.*",
    "singleuser.image.name", "singleuser.image.tag", "singleuser.image.pullPolicy",
    "singleuser.defaultUrl", "singleuser.startTimeout", "singleuser.cmd",
    "singleuser.memory.guarantee", "singleuser.memory.limit",
    "singleuser.cpu.guarantee", "singleuser.cpu.limit",
    "singleuser.storage.type", "singleuser.storage.capacity",
    "singleuser.lifecycleHooks.postStart.*", "singleuser.extraEnv.*",
    "cull.enabled", "cull.timeout", "cull.every", "cull.maxAge", "cull.users",
    "prePuller.hook.enabled", "prePuller.continuous.enabled",
    "scheduling.userScheduler.enabled", "scheduling.podPriority.enabled",
    "scheduling.userPlaceholder.enabled", "scheduling.userPlaceholder.replicas",
}


def _leaves(tree: dict, prefix: str = ""):
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            yield from _leaves(value, path + ".")
        else:
            yield path


def _documented(path: str) -> bool:
    return any(path == key or (key.endswith(".*") and path.startswith(key[:-1]))
               for key in DOCUMENTED)


def _bytes(quantity: str) -> float:
    match = re.fullmatch(r"(\d+(?:\.\d+)?)([KMGT]i?)?", str(quantity))
    assert match, f"not a Kubernetes memory quantity: {quantity!r}"
    number, unit = float(match.group(1)), match.group(2) or ""
    powers = {"K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "Ki": 2**10, "Mi": 2**20, "Gi": 2**30,
              "Ti": 2**40, "": 1}
    return number * powers[unit]


def test_kubernetes_values_use_only_documented_keys():
    values = yaml.safe_load((KUBERNETES / "config.yaml").read_text())
    unknown = [path for path in _leaves(values) if not _documented(path)]
    assert not unknown, f"keys the chart does not document: {unknown}"
    for section in values["hub"]["config"]:
        assert section[0].isupper(), f"hub.config.{section}: not a traitlets class name"


def test_kubernetes_values_guarantee_what_a_student_needs_and_limit_it():
    values = yaml.safe_load((KUBERNETES / "config.yaml").read_text())
    user = values["singleuser"]
    assert 0 < _bytes(user["memory"]["guarantee"]) <= _bytes(user["memory"]["limit"])
    assert 0 < user["cpu"]["guarantee"] <= user["cpu"]["limit"]
    assert user["storage"]["type"] == "dynamic"
    assert values["cull"]["enabled"] is True and values["cull"]["timeout"] > 0
    command = " ".join(user["lifecycleHooks"]["postStart"]["exec"]["command"])
    assert "nbgitpuller.pull" in command and "|| true" in command
    assert user["defaultUrl"].startswith("/lab/tree/splinekit/lessons/")
    config = values["hub"]["config"]
    assert config["JupyterHub"]["authenticator_class"].endswith("FirstUseAuthenticator")
    assert config["KubeSpawner"]["notebook_dir"] == "/home/jovyan"


def test_the_image_recipe_builds_from_binder_and_adds_the_lesson_puller():
    script = (KUBERNETES / "build-image").read_text()
    assert "jupyter-repo2docker" in script and "--target-repo-dir /srv/splinekit" in script
    assert "image-appendix.dockerfile" in script
    appendix = (KUBERNETES / "image-appendix.dockerfile").read_text()
    assert re.search(r"pip install .*nbgitpuller==\d", appendix)
    assert (ROOT / "binder" / "requirements.txt").exists()


def test_kubernetes_hub_config_names_traits_that_exist():
    """hub.config passes traitlets settings through: each must be a trait of
    its class (KubeSpawner is not installed here: its own ``working_dir`` is
    checked against kubespawner 7's source, the rest are Spawner traits)."""
    from firstuseauthenticator import FirstUseAuthenticator
    from jupyterhub.app import JupyterHub
    from jupyterhub.auth import Authenticator
    from jupyterhub.spawner import Spawner

    classes = {"JupyterHub": JupyterHub, "Authenticator": Authenticator,
               "FirstUseAuthenticator": FirstUseAuthenticator, "KubeSpawner": Spawner}
    kubespawner_own = {"working_dir"}
    values = yaml.safe_load((KUBERNETES / "config.yaml").read_text())
    for section, settings in values["hub"]["config"].items():
        traits = classes[section].class_traits(config=True)
        for name in settings:
            if section == "KubeSpawner" and name in kubespawner_own:
                continue
            assert name in traits, f"hub.config.{section}.{name} is not a trait"


@pytest.mark.parametrize("auth,spawner", [("firstuse", "local"), ("native", "systemd"),
                                          ("dummy", "local")])
def test_one_machine_config_names_traits_that_exist(tmp_path, auth, spawner):
    from firstuseauthenticator import FirstUseAuthenticator
    from jupyterhub.app import JupyterHub
    from jupyterhub.auth import Authenticator
    from jupyterhub.proxy import ConfigurableHTTPProxy
    from jupyterhub.spawner import SimpleLocalProcessSpawner, Spawner
    from nativeauthenticator import NativeAuthenticator
    from systemdspawner import SystemdSpawner

    classes = {c.__name__: c for c in (JupyterHub, Authenticator, FirstUseAuthenticator,
                                       NativeAuthenticator, ConfigurableHTTPProxy, Spawner,
                                       SimpleLocalProcessSpawner, SystemdSpawner)}
    students = tmp_path / "students.txt"
    students.write_text("ada\n")
    done = load_one_machine(tmp_path, SPLINEKIT_HUB_AUTH=auth, SPLINEKIT_HUB_SPAWNER=spawner,
                            SPLINEKIT_HUB_IP="127.0.0.1", SPLINEKIT_STUDENTS=str(students))
    assert done.returncode == 0, done.stderr
    for section, settings in json.loads(done.stdout).items():
        traits = classes[section].class_traits(config=True)
        unknown = sorted(set(settings) - set(traits))
        assert not unknown, f"{section}: {unknown} are not traits"


def test_one_machine_config_refuses_to_start_without_the_proxy(tmp_path):
    if PROXY.exists() or shutil.which("configurable-http-proxy"):
        pytest.skip("configurable-http-proxy is installed here")
    done = load_one_machine(tmp_path, proxy=False, SPLINEKIT_HUB_SPAWNER="local")
    assert done.returncode != 0
    assert "configurable-http-proxy not found: run deploy/one-machine/setup" in done.stderr


# -- graded sheets: nbgrader per role -------------------------------------------------
GRADING = ONE_MACHINE / "grading"

_ROLES = textwrap.dedent("""
    import json, sys, types
    from traitlets.config.loader import PyFileConfigLoader
    config = PyFileConfigLoader(sys.argv[1]).load_config()
    environment = config.Spawner.environment
    out = {}
    for name in sys.argv[2:]:
        spawner = types.SimpleNamespace(user=types.SimpleNamespace(name=name))
        out[name] = {k: v(spawner) if callable(v) else v for k, v in environment.items()
                     if k.startswith(("SPLINEKIT_", "JUPYTER_"))}
    print(json.dumps(out))
""")


def _roles(tmp_path: pathlib.Path, **env: str) -> dict:
    """The environment the hub gives the servers of ada (a student) and grace
    (a teacher), with the role hooks of its configuration called."""
    students, teachers = tmp_path / "students.txt", tmp_path / "teachers.txt"
    students.write_text("ada\n")
    teachers.write_text("Grace\n")
    environment = {k: v for k, v in os.environ.items() if not k.startswith("SPLINEKIT_")}
    environment.update(SPLINEKIT_HUB_STATE=str(tmp_path / "state"), SPLINEKIT_HUB_SPAWNER="local",
                       SPLINEKIT_STUDENTS=str(students), SPLINEKIT_TEACHERS=str(teachers),
                       PATH=f"{tmp_path / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}", **env)
    (tmp_path / "bin").mkdir(exist_ok=True)
    (tmp_path / "bin" / "configurable-http-proxy").write_text("#!/bin/sh\nexit 1\n")
    (tmp_path / "bin" / "configurable-http-proxy").chmod(0o755)
    done = subprocess.run([sys.executable, "-c", _ROLES, str(ONE_MACHINE / "jupyterhub_config.py"),
                           "ada", "grace"], env=environment, capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_teachers_get_the_formgrader_settings_students_the_assignment_list(tmp_path):
    roles = _roles(tmp_path)
    assert roles["grace"]["SPLINEKIT_ROLE"] == "teacher"
    assert roles["ada"]["SPLINEKIT_ROLE"] == "student"
    assert roles["grace"]["JUPYTER_CONFIG_PATH"] == str(GRADING / "teacher")
    assert roles["ada"]["JUPYTER_CONFIG_PATH"] == str(GRADING / "student")
    assert roles["ada"]["SPLINEKIT_EXCHANGE"] == roles["grace"]["SPLINEKIT_EXCHANGE"]
    exchange = pathlib.Path(roles["ada"]["SPLINEKIT_EXCHANGE"])
    # made at the hub's start, writable by every student as nbgrader requires
    assert exchange.is_dir() and stat.S_IMODE(exchange.stat().st_mode) == 0o777
    assert exchange == (tmp_path / "state" / "exchange").resolve()
    assert roles["ada"]["SPLINEKIT_COURSE"] == "splinekit"


def test_a_class_without_graded_sheets_leaves_nbgrader_off_for_students(tmp_path):
    roles = _roles(tmp_path, SPLINEKIT_GRADED_SHEETS="no")
    assert roles["ada"]["JUPYTER_CONFIG_PATH"] == str(GRADING / "off")
    assert roles["grace"]["JUPYTER_CONFIG_PATH"] == str(GRADING / "teacher")
    page = json.loads((GRADING / "off" / "labconfig" / "page_config.json").read_text())
    assert page["disabledExtensions"] == {"@jupyter/nbgrader": True,
                                          "@jupyter-notebook/lab-extension": True}
    server = json.loads((GRADING / "off" / "jupyter_server_config.json").read_text())
    extensions = server["ServerApp"]["jpserver_extensions"]
    assert {name: on for name, on in extensions.items() if name.startswith("nbgrader")} == {
        f"nbgrader.server_extensions.{name}": False
        for name in ("formgrader", "course_list", "validate_assignment", "assignment_list")}


def test_a_students_jupyterlab_has_no_grading_ui_they_do_not_need():
    page = json.loads((GRADING / "student" / "labconfig" / "page_config.json").read_text())
    disabled = {name for name, off in page["disabledExtensions"].items() if off}
    assert disabled == {"@jupyter/nbgrader:formgrader", "@jupyter/nbgrader:course-list",
                        "@jupyter/nbgrader:create-assignment",
                        "@jupyter/nbgrader:validate-assignment",
                        "@jupyter-notebook/lab-extension"}
    server = json.loads((GRADING / "student" / "jupyter_server_config.json").read_text())
    extensions = server["ServerApp"]["jpserver_extensions"]
    assert extensions["nbgrader.server_extensions.assignment_list"] is True
    for name in ("formgrader", "course_list", "validate_assignment"):
        assert extensions[f"nbgrader.server_extensions.{name}"] is False
    # the teacher's folder disables nothing
    assert not (GRADING / "teacher" / "labconfig").exists()


def test_the_lab_extensions_a_student_loses_are_nbgraders_own_plugin_names():
    """The names in page_config.json are the plugins nbgrader's lab extension
    and Notebook 7's register (a misspelt name would disable nothing)."""
    pytest.importorskip("nbgrader")
    labextensions = pathlib.Path(sys.prefix) / "share" / "jupyter" / "labextensions"
    code = "".join(path.read_text(errors="replace")
                   for path in (labextensions / "@jupyter" / "nbgrader" / "static").glob("*.js"))
    names = [name for role in ("student", "off") for name in json.loads(
        (GRADING / role / "labconfig" / "page_config.json").read_text())["disabledExtensions"]]
    for name in names:
        if name.startswith("@jupyter/nbgrader:"):
            assert f'id:"{name}"' in code or f'"{name}"' in code, name
        else:
            assert (labextensions / name / "package.json").exists(), name


def _nbgrader_config(role: str, home: pathlib.Path, course_config: bool) -> dict:
    if course_config:
        (home / "course").mkdir(parents=True)
        shutil.copy(ROOT / "assignments" / "nbgrader_config.py", home / "course")
    script = textwrap.dedent("""
        import json, sys
        from traitlets.config.loader import PyFileConfigLoader
        config = PyFileConfigLoader(sys.argv[1]).load_config()
        print(json.dumps({k: {n: v for n, v in dict(s).items()} for k, s in config.items()},
                         default=repr))
    """)
    environment = dict(os.environ, HOME=str(home), SPLINEKIT_EXCHANGE=str(home / "exchange"),
                       SPLINEKIT_COURSE="splinekit", JUPYTERHUB_USER=home.name)
    done = subprocess.run([sys.executable, "-c", script,
                           str(GRADING / role / "nbgrader_config.py")],
                          env=environment, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_nbgrader_settings_per_role(tmp_path):
    student = _nbgrader_config("student", tmp_path / "ada", course_config=False)
    assert student["Exchange"]["root"] == str(tmp_path / "ada" / "exchange")
    assert student["CourseDirectory"] == {"course_id": "splinekit", "student_id": "ada"}
    teacher = _nbgrader_config("teacher", tmp_path / "grace", course_config=True)
    assert teacher["CourseDirectory"]["root"] == str(tmp_path / "grace" / "course")
    assert teacher["CourseDirectory"]["course_id"] == "splinekit"
    # the course directory's own settings come along (how sheets are generated)
    assert teacher["ClearSolutions"]["code_stub"] == {"python": ""}
    for config in (student, teacher):
        from nbgrader.coursedir import CourseDirectory
        from nbgrader.exchange.default.exchange import Exchange
        from nbgrader.preprocessors import ClearSolutions

        classes = {"CourseDirectory": CourseDirectory, "Exchange": Exchange,
                   "ClearSolutions": ClearSolutions}
        for section, settings in config.items():
            traits = classes[section].class_traits(config=True)
            assert set(settings) <= set(traits), (section, set(settings) - set(traits))


def test_a_teachers_server_may_frame_its_own_formgrader_students_keep_the_hubs_rule():
    script = textwrap.dedent("""
        import json, sys
        from traitlets.config.loader import PyFileConfigLoader
        config = PyFileConfigLoader(sys.argv[1]).load_config()
        print(json.dumps(config.ServerApp.tornado_settings))
    """)
    done = subprocess.run([sys.executable, "-c", script,
                           str(GRADING / "teacher" / "jupyter_server_config.py")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    headers = json.loads(done.stdout)["headers"]
    assert headers["Content-Security-Policy"] == "frame-ancestors 'self'"
    assert not (GRADING / "student" / "jupyter_server_config.py").exists()


@pytest.mark.parametrize("role", ["teacher", "student"])
def test_a_teacher_gets_a_course_directory_from_the_lessons_a_student_does_not(tmp_path, role):
    notebook = "assignments/source/sheet05/sheet05_bspline.ipynb"
    upstream = _repository(tmp_path / "course-repo", {
        "assignments/nbgrader_config.py": "c = get_config()\n", notebook: "{}\n"})
    shim = _shim(tmp_path, "PATH=$PATH")
    home = tmp_path / "home"
    home.mkdir()
    printed = _start_server(home, upstream, shim, SPLINEKIT_ROLE=role)
    # the hub's venv first on the PATH (nbgrader runs alembic by name)
    assert printed.strip().startswith(f"PATH={tmp_path}{os.pathsep}")
    course = home / "course"
    if role == "student":
        assert not course.exists()
        return
    assert (course / "source" / "sheet05" / "sheet05_bspline.ipynb").read_text() == "{}\n"
    assert (course / "nbgrader_config.py").exists()
    # later starts leave the teacher's course directory as it is
    (course / "source" / "sheet05" / "sheet05_bspline.ipynb").write_text("edited\n")
    _start_server(home, upstream, shim, SPLINEKIT_ROLE=role)
    assert (course / "source" / "sheet05" / "sheet05_bspline.ipynb").read_text() == "edited\n"


# -- graded sheets on Kubernetes: a second values file ----------------------------------
#: Further value keys the nbgrader values use, as the chart's values.yaml
#: documents them (hub.extraConfig: named Python snippets run at the end of
#: the hub's configuration; the extra volumes of every user pod).
DOCUMENTED_NBGRADER = {
    "hub.extraConfig.*", "singleuser.extraEnv.*", "singleuser.lifecycleHooks.postStart.*",
    "singleuser.storage.extraVolumes", "singleuser.storage.extraVolumeMounts",
}


def _nbgrader_values() -> dict:
    return yaml.safe_load((KUBERNETES / "nbgrader.yaml").read_text())


def test_kubernetes_nbgrader_values_use_only_documented_keys():
    unknown = [path for path in _leaves(_nbgrader_values())
               if not any(path == key or (key.endswith(".*") and path.startswith(key[:-1]))
                          for key in DOCUMENTED_NBGRADER)]
    assert not unknown, f"keys the chart does not document: {unknown}"


def test_kubernetes_nbgrader_mounts_one_shared_exchange_everyone_writes():
    values = _nbgrader_values()["singleuser"]
    (volume,) = values["storage"]["extraVolumes"]
    (mount,) = values["storage"]["extraVolumeMounts"]
    assert mount["name"] == volume["name"]
    assert mount["mountPath"] == values["extraEnv"]["SPLINEKIT_EXCHANGE"]
    claim = yaml.safe_load((KUBERNETES / "nbgrader-exchange.yaml").read_text())
    assert claim["kind"] == "PersistentVolumeClaim"
    assert claim["metadata"]["name"] == volume["persistentVolumeClaim"]["claimName"]
    assert claim["spec"]["accessModes"] == ["ReadWriteMany"]
    appendix = (KUBERNETES / "image-appendix.dockerfile").read_text()
    assert re.search(r"NB_PYTHON_PREFIX\}/bin/pip install .*nbgrader==0\.9\.\d", appendix)


def test_kubernetes_nbgrader_gives_the_admins_the_teachers_settings():
    import types

    from traitlets.config import Config

    config = Config()
    admins = yaml.safe_load((KUBERNETES / "config.yaml").read_text())["hub"]["config"][
        "Authenticator"]["admin_users"]
    config.Authenticator.admin_users = admins
    (snippet,) = _nbgrader_values()["hub"]["extraConfig"].values()
    exec(compile(snippet, "hub.extraConfig", "exec"), {"c": config})  # noqa: S102
    hook = config.KubeSpawner.pre_spawn_hook
    for name, role in ((admins[0], "teacher"), ("student01", "student")):
        spawner = types.SimpleNamespace(user=types.SimpleNamespace(name=name), environment={})
        hook(spawner)
        assert spawner.environment["SPLINEKIT_ROLE"] == role
        folder = spawner.environment["JUPYTER_CONFIG_PATH"]
        assert folder == f"/srv/splinekit/deploy/one-machine/grading/{role}"
        assert (ROOT / folder.removeprefix("/srv/splinekit/")).is_dir()


def test_kubernetes_nbgrader_post_start_keeps_the_lesson_pull_and_adds_the_course(tmp_path):
    hook = _nbgrader_values()["singleuser"]["lifecycleHooks"]["postStart"]["exec"]["command"]
    plain = yaml.safe_load((KUBERNETES / "config.yaml").read_text())["singleuser"][
        "lifecycleHooks"]["postStart"]["exec"]["command"]
    assert hook[:2] == plain[:2] == ["sh", "-c"]
    pull = re.search(r"python -m nbgitpuller\.pull \S+ \S+ \S+", plain[2]).group(0)
    assert pull in hook[2]
    assert "cp -R splinekit/assignments/source course/source" in hook[2]
    script = tmp_path / "post-start.sh"
    script.write_text(hook[2] + "\n")
    syntax = subprocess.run(["sh", "-n", str(script)], capture_output=True, text=True)
    assert syntax.returncode == 0, syntax.stderr
    # run it in a home of its own (the pull fails offline, which the hook tolerates)
    for role in ("teacher", "student"):
        home = tmp_path / role
        (home / "splinekit" / "assignments" / "source" / "sheet05").mkdir(parents=True)
        (home / "splinekit" / "assignments" / "nbgrader_config.py").write_text("c = 1\n")
        local = hook[2].replace("cd /home/jovyan", f"cd {home}").replace(
            "python -m nbgitpuller.pull", "false")
        done = subprocess.run(["sh", "-c", local], env=dict(os.environ, SPLINEKIT_ROLE=role),
                              capture_output=True, text=True, timeout=60)
        assert done.returncode == 0, done.stderr
        assert (home / "course" / "source" / "sheet05").is_dir() == (role == "teacher")
