# The HTTP service arrives with its own issue; nothing is built here yet.
