# One address for every replica; any pod answers any request.
apiVersion: v1
kind: Service
metadata:
  name: drcore
  labels:
    app.kubernetes.io/name: drcore
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: drcore
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
