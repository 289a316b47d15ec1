"""drcore's HTTP service: the Dutch-roll evaluation of the ``drcore`` library behind FastAPI.

The ASGI application is ``service.main:app``; ``python -m service`` serves it with uvicorn.
"""
