/PROG  GRIP_PULSE	  Macro
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "close and open";
PROG_SIZE	= 412;
CREATE		= DATE 24-05-02  TIME 10:20:00;
MODIFIED	= DATE 24-05-02  TIME 10:20:00;
FILE_NAME	= GRIP_PUL;
VERSION		= 0;
LINE_COUNT	= 8;
MEMORY_SIZE	= 760;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= *,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
/APPL
/MN
   1:  !close, hold, open: no motion ;
   2:  RO[2]=OFF ;
   3:  RO[1]=ON ;
   4:  WAIT    .50(sec) ;
   5:  RO[1]=OFF ;
   6:  RO[2]=ON ;
   7:  WAIT    .50(sec) ;
   8:  END ;
/POS
/END
