# ClusterIP Service in front of the tpps pods (put an Ingress or LoadBalancer in front of it
# for outside traffic). Only ready pods (readinessProbe on /readyz) receive requests.
apiVersion: v1
kind: Service
metadata:
  name: tpps
  labels: {app.kubernetes.io/name: tpps}
spec:
  type: ClusterIP
  selector: {app.kubernetes.io/name: tpps}
  ports:
    - {name: http, port: 80, targetPort: http, protocol: TCP}
