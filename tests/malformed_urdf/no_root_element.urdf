<?xml version="1.0"?>
<!-- a comment, and no element at all -->
