/PROG  TSREG_L	  Macro
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "edited on TP";
PROG_SIZE	= 1544;
CREATE		= DATE 24-05-02  TIME 10:11:12;
MODIFIED	= DATE 24-05-03  TIME 08:09:10;
FILE_NAME	= TSREG_L;
VERSION		= 0;
LINE_COUNT	= 25;
MEMORY_SIZE	= 1980;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= 1,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
LOCAL_REGISTERS	= 0,0,0;
/APPL
/APPL

AUTO_SINGULARITY_HEADER;
  ENABLE_SINGULARITY_AVOIDANCE   : TRUE;
/MN
   1:  !******************************** ;
   2:  !tsreg left arm, three grasps, ok ;
   3:  !******************************** ;
   4:  UFRAME_NUM=1 ;
   5:  UTOOL_NUM=1 ;
   6:  PAYLOAD[1:EMPTY GRIPPER] ;
   7:J P[1:HOME] 30% FINE    ;
   8:   ;
   9:  PR[1:ROW START]=P[2:row start]    ;
  10:  PR[2:Z UP]=PR[1:ROW START]-PR[1:ROW START]    ;
  11:  PR[3:TOOL BACK]=PR[2:Z UP]    ;
  12:  PR[2,3:Z UP]=60    ;
  13:  PR[3,3:TOOL BACK]=(-60)    ;
  14:  R[1:count]=0    ;
  15:  LBL[1:NEXT SPOT] ;
  16:J PR[1:ROW START] 30% FINE Tool_Offset,PR[3:TOOL BACK]    ;
  17:L PR[1:ROW START] 80mm/sec FINE    ;
  18:  CALL GRIP_PULSE    ;
  19:L PR[1:ROW START] 80mm/sec FINE Offset,PR[2:Z UP]    ;
  20:  PR[1,2:ROW START]=PR[1,2:ROW START]-50    ;
  21:  R[1:count]=R[1:count]+1    ;
  22:  IF R[1:count]<3,JMP LBL[1] ;
  23:   ;
  24:J P[1:HOME] 30% FINE    ;
  25:  END ;
/POS
P[1:"HOME"]{
   GP1:
	UF : 1, UT : 1,
	J1=      .000 deg,	J2=      .000 deg,	J3=      .000 deg,
	J4=      .000 deg,	J5=   -90.000 deg,	J6=      .000 deg
};
P[2:"row start"]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =   650.000  mm,	Y =   250.000  mm,	Z =     5.000  mm,
	W =   180.000 deg,	P =      .000 deg,	R =     -.500 deg
};
/END
