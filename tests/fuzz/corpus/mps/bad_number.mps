NAME          BADNUM
ROWS
 N  COST
 L  LIM1
COLUMNS
    X1        COST         1.0   LIM1         1.2.3
RHS
    RHS       LIM1         4.0
ENDATA
