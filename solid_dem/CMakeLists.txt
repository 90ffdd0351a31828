# Placeholder until the solid library lands.
