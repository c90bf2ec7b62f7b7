NAME          TRUNC2
ROWS
 N  COST
 L  LIM1
COLUMNS
    X1        COST         1.0   LIM1