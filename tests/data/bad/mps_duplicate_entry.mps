NAME          DUP
ROWS
 N  COST
 L  LIM1
COLUMNS
    X1        COST         1.0   LIM1         1.0
    X1        LIM1         2.0
RHS
    RHS       LIM1         4.0
ENDATA
