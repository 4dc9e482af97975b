# The notebooks' kernels during the docs build (docs/conf.py points IPYTHONDIR at a copy of this file): the kernel
# runs on localhost for the build's few minutes, so its notice that TCP is not encrypted is left out of the build's
# output; every other message of the kernel still shows.
import logging


class _NoTcpNotice(logging.Filter):
    def filter(self, record):
        return "running over TCP without encryption" not in record.getMessage()


logging.getLogger("IPKernelApp").addFilter(_NoTcpNotice())
