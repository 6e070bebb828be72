# tools/: command-line programs. Each adds its executable here.
#@TOOLS@
