"""The FOON explorer: a local web app over a knowledge base (``foonlogic explore``).

- :mod:`.index`  what the page reads, indexed once per hierarchy level;
- :mod:`.api`    the Starlette app: the page, its static files, the JSON API;
- :mod:`.server` binding, printing the URL, serving until Ctrl-C/SIGTERM.

The page (``static/``) draws graphs with Cytoscape.js, vendored in
``static/vendor/`` with its licence: nothing is fetched from the internet.
"""

__all__: list[str] = []
