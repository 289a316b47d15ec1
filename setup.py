"""The one thing pyproject.toml cannot yet say without an experimental table: the C helper.

``drcore._splice`` is optional: where there is no compiler the install still succeeds and
``drcore.report_json`` takes its pure-Python path (the same bytes, slower).
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("drcore._splice", ["src/drcore/_splice.c"], optional=True)])
