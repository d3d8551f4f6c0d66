# esm_control: the control laws (see issue 2).
