extends: default
rules:
  line-length:
    max: 100
  document-start: disable
  truthy:
    check-keys: false
