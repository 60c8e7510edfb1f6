# nbgrader's exchange on Kubernetes: one volume that every user pod mounts
# read-write at /srv/nbgrader/exchange (nbgrader.yaml). It needs a storage
# class that offers ReadWriteMany (NFS, CephFS, Azure Files, EFS, Filestore);
# put its name below. Create it once, in the hub's namespace:
#
#   kubectl --namespace splinekit apply -f deploy/kubernetes/nbgrader-exchange.yaml
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: nbgrader-exchange
spec:
  accessModes:
    - ReadWriteMany
  storageClassName: nfs-client  # a ReadWriteMany class of your cluster
  resources:
    requests:
      storage: 5Gi
