# Two drcore replicas behind nginx on http://127.0.0.1:8080:
#   docker compose -f deploy/compose.yaml up --build
# The replicas keep no state: nginx spreads requests over them, and sends a request that meets
# a refused connection, a timeout or a 503 to the other (the evaluations are pure).
name: drcore
services:
  drcore:
    build:
      context: ..
      dockerfile: Dockerfile
    image: drcore:1.0.0
    environment:
      DRCORE_WORKERS: "1"
      DRCORE_PORT: "8000"
    deploy:
      replicas: 2
      resources:
        limits:
          memory: 1g
    expose:
      - "8000"
    restart: unless-stopped
  proxy:
    image: nginx:1.27-alpine
    depends_on:
      drcore:
        condition: service_healthy
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - ./nginx.conf:/etc/nginx/conf.d/default.conf:ro
    restart: unless-stopped
