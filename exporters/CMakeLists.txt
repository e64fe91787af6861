# Filled by the exporters work.
