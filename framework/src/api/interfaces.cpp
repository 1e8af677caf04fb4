// Key functions of the plugin interfaces live here, in libgranum, so each vtable and typeinfo exists once.
