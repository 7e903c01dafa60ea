"""ubibot: the command-line tool and glue around the RTL, the models and the harness."""
__version__ = "0.1.0"
