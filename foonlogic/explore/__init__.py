"""The FOON explorer: a local web app over a knowledge base (``foonlogic explore``).

- :mod:`.index`  what the page reads, indexed once per hierarchy level;
- :mod:`.api`    the Starlette app: the page, its static files, the JSON API;
- :mod:`.requests` reading a request's JSON body and fields, :class:`~.requests.ApiError`.

It is served as every foonlogic server is (:mod:`foonlogic.serving`:
:func:`~foonlogic.serving.listen_socket`, :func:`~foonlogic.serving.serve_app`).

The page (``static/``) draws graphs with Cytoscape.js, vendored in
``static/vendor/`` with its licence: nothing is fetched from the internet.
"""

__all__: list[str] = []
