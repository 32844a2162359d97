# Speed against accuracy (issue 7): resolution x solve mode x backend.
