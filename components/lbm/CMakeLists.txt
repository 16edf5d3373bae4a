# components/lbm: its library, validation cases and the thin executable (see docs/).
