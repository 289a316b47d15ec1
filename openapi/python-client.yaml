# openapi-python-client reads no image/svg+xml body: the chart operations' SVG comes back as
# bytes (a File), as an application/octet-stream answer would.
content_type_overrides:
  image/svg+xml: application/octet-stream
