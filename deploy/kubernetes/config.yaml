# Zero to JupyterHub (Helm chart "jupyterhub", version 4) values for a class
# working through the splinekit lessons. Install:
#
#   helm upgrade --install splinekit-hub jupyterhub \
#     --repo https://hub.jupyter.org/helm-chart/ --version 4.3.1 \
#     --namespace splinekit --create-namespace --values deploy/kubernetes/config.yaml
#
# Before that: build and push the students' image (deploy/kubernetes/build-image)
# and put its name and tag below; put the class list into
# hub.config.Authenticator. See deploy/README.md for the sizing rule the
# resources below come from.

hub:
  config:
    JupyterHub:
      # each listed student chooses a password at the first login
      authenticator_class: firstuseauthenticator.FirstUseAuthenticator
    FirstUseAuthenticator:
      create_users: false
      min_password_length: 8
      dbm_path: /srv/jupyterhub/passwords.dbm  # on the hub's volume
    Authenticator:
      admin_users:
        - teacher
      allowed_users:  # the class list
        - teacher
        - student01
        - student02
    KubeSpawner:
      # the repository sits in the image at /srv/splinekit; students work in
      # their own volume at /home/jovyan
      working_dir: /home/jovyan
      notebook_dir: /home/jovyan
      args:
        # a kernel left idle (another lesson opened, tab closed) gives its memory back
        - --MappingKernelManager.cull_idle_timeout=1200
        - --MappingKernelManager.cull_interval=120

singleuser:
  image:
    # built from binder/ by repo2docker: deploy/kubernetes/build-image
    name: registry.example.org/splinekit-classroom
    tag: "0.1.0"
  defaultUrl: /lab/tree/splinekit/lessons/00_start_here.ipynb
  startTimeout: 300
  # the sizing rule (deploy/README.md): a student with lesson 05 open uses
  # about 300 MB (server + kernel); dragging lesson 05's figures takes 0.01
  # of a core (the page draws what moves), a class's arrival about 11 CPU
  # seconds a student, and a figure whose kernel draws what moves 0.16 of a
  # core for 10 kernel updates/s; one student alone may take up to 0.4
  memory:
    guarantee: 350M
    limit: 1G
  cpu:
    guarantee: 0.2
    limit: 1.0
  storage:
    type: dynamic
    capacity: 1Gi
  lifecycleHooks:
    postStart:
      exec:
        # first start: clone the lessons into ~/splinekit; later starts: merge
        # new commits, keeping the student's changes (nbgitpuller's rules)
        command:
          - sh
          - -c
          - >-
            cd /home/jovyan &&
            python -m nbgitpuller.pull https://github.com/splinekit/splinekit main splinekit
            > .splinekit-pull.log 2>&1 || true

cull:
  enabled: true
  timeout: 3600  # stop a server idle for an hour
  every: 300

prePuller:
  hook:
    enabled: true
  continuous:
    enabled: true

scheduling:
  userScheduler:
    enabled: true
  podPriority:
    enabled: true
  userPlaceholder:
    enabled: true
    replicas: 4
