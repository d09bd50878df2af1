"""The web explorer of ``epiplan serve``: a Starlette app over the two libraries' public APIs.

* :mod:`epiplan.web.examples` -- the shipped examples, chosen by name (no request names a file);
* :mod:`epiplan.web.models` -- the Models page's work: check, picture, announce and update;
* :mod:`epiplan.web.missions` -- missions run in worker threads, with progress, a time limit and questions;
* :mod:`epiplan.web.app` -- the routes, the JSON API and its limits (imports Starlette).

Only :mod:`epiplan.web.app` needs the ``web`` extra.
"""
