NAME          NOCOLS
ROWS
 N  COST
 L  LIM1
RHS
    RHS       LIM1         4.0
ENDATA
