# The notebooks' kernels during the docs build (docs/conf.py points IPYTHONDIR at a copy of this file): the kernel
# runs on localhost for the build's few minutes, so its notice that TCP is not encrypted is left out of the build's
# output; every other message of the kernel still shows.
import logging


class _NoTcpNotice(logging.Filter):
    def filter(self, record):
        return "running over TCP without encryption" not in record.getMessage()


logging.getLogger("IPKernelApp").addFilter(_NoTcpNotice())

# the notebooks' matplotlib figures as SVG: vector on the site, as the pictures of docs/img are (a PDF beside a 300 dpi
# PNG), where the inline default is a 100 dpi PNG
c = get_config()  # noqa: F821  (IPython's config files are run with get_config defined)
c.InlineBackend.figure_formats = {"svg"}
