"""The course website: the executed lessons, the glossary and the API
reference as a static site, with the lessons' JupyterLite copy under
``lite/``. Build it with ``python -m docs``."""
