# Filled by the plugin work.
