# Graded sheets (nbgrader) on Zero to JupyterHub: a second values file, given
# after config.yaml (helm ... --values config.yaml --values nbgrader.yaml).
# See deploy/README.md, "Graded sheets on Kubernetes", for what else it needs
# (the shared volume of nbgrader-exchange.yaml; nbgrader in the image).
#
# The exchange is the default one, a folder every user pod mounts: a
# ReadWriteMany volume (nbgrader-exchange.yaml). Every pod runs as jovyan
# (uid 1000), so the folder's permissions are the same for all; students
# submit under their hub name (grading/student/nbgrader_config.py).

hub:
  extraConfig:
    # teachers (the admins) get the formgrader, students the assignment list:
    # the same settings per role as on one machine, from the repository in the
    # image (/srv/splinekit)
    splinekit-nbgrader: |
      teachers = set(c.Authenticator.admin_users)

      def splinekit_nbgrader_role(spawner):
          role = "teacher" if spawner.user.name in teachers else "student"
          spawner.environment["SPLINEKIT_ROLE"] = role
          spawner.environment["JUPYTER_CONFIG_PATH"] = (
              f"/srv/splinekit/deploy/one-machine/grading/{role}")

      c.KubeSpawner.pre_spawn_hook = splinekit_nbgrader_role

singleuser:
  extraEnv:
    SPLINEKIT_EXCHANGE: /srv/nbgrader/exchange
    SPLINEKIT_COURSE: splinekit
  storage:
    extraVolumes:
      - name: nbgrader-exchange
        persistentVolumeClaim:
          claimName: nbgrader-exchange
    extraVolumeMounts:
      - name: nbgrader-exchange
        mountPath: /srv/nbgrader/exchange
  lifecycleHooks:
    postStart:
      exec:
        # config.yaml's lesson pull, then a teacher's course directory from the
        # lessons' assignments/ at the first start (as deploy/one-machine/singleuser)
        command:
          - sh
          - -c
          - >-
            cd /home/jovyan &&
            { python -m nbgitpuller.pull https://github.com/splinekit/splinekit main splinekit
            > .splinekit-pull.log 2>&1 || true; } &&
            if [ "$SPLINEKIT_ROLE" = teacher ] && [ ! -e course ]
            && [ -d splinekit/assignments/source ]; then
            mkdir -p course && cp splinekit/assignments/nbgrader_config.py course/ &&
            cp -R splinekit/assignments/source course/source; fi
