# Appended by repo2docker (--appendix) to the image it builds from binder/:
# nbgitpuller pulls each student's lessons when their server starts (the
# image's base, buildpack-deps, already has git).
RUN ${KERNEL_PYTHON_PREFIX}/bin/pip install --no-cache-dir nbgitpuller==1.3.0
# nbgrader for the graded sheets (deploy/kubernetes/nbgrader.yaml), beside
# the JupyterLab of the server; with binder/'s pins it resolves to Notebook 7.6
RUN ${NB_PYTHON_PREFIX}/bin/pip install --no-cache-dir nbgrader==0.9.6
