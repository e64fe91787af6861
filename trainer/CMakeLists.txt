# Filled by the trainer work.
