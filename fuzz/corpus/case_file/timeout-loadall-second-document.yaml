# Pourul :iman Calibration) re5 .38
    static_friction: 0rom aom 6x as åhe paper does for
,# Calibration) re5 .38
    static_friction: 0rom aom a 